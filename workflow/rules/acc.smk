# The averaged curvature criterion on a condition's full-coverage rotation field: every
# range of a study by its exact one-way voltage in one job, the ACC choice among them;
# then, where ranges were run two-way, their true voltages beside the one-way ones.


# a checkpoint: whether the best range is the ACC range (one run for both) is known
# only once the ranking exists
checkpoint acc_rank:
    input:
        record,
    priority: range_priority
    output:
        choice=f"{COND_DIR}/acc/{{study}}/choice_{{study}}.json",
        table=f"{COND_DIR}/acc/{{study}}/ranking_{{study}}.csv",
        ranges=f"{COND_DIR}/acc/{{study}}/ranges_{{study}}.json",
        figure=report(
            f"{COND_DIR}/acc/{{study}}/ranking_{{study}}.png",
            caption="../report/ranking.rst",
            category="Electrode ranking",
            subcategory="{condition}",
            labels={"condition": "{condition}", "figure": "ranking {study}"},
        ),
    params:
        out=f"{COND_DIR}/acc/{{study}}",
        options=(
            "--coverage " + " ".join(str(c) for c in config["coverages"])
            + " --x-mid " + " ".join(str(x) for x in config["x_mid"])
            + f" --length {config['electrode_length']}"
        ),
    log:
        f"logs/{NAME}/{{condition}}/acc_{{study}}.log",
    benchmark:
        f"{COND_DIR}/benchmarks/acc_{{study}}.tsv"
    conda:
        "../envs/peh-acc.yaml"
    shell:
        "python -m acc rank {input} --study {wildcards.study} --out {params.out} "
        "{params.options} > {log} 2>&1 || {{ tail -n 5 {log} >&2; exit 1; }}"


rule two_way_ranges:
    input:
        choice=f"{COND_DIR}/acc/{{study}}/choice_{{study}}.json",
        table=f"{COND_DIR}/acc/{{study}}/ranking_{{study}}.csv",
        ranges=range_summaries,
    output:
        f"{COND_DIR}/acc/{{study}}/two_way_{{study}}.csv",
    log:
        f"logs/{NAME}/{{condition}}/two_way_{{study}}.log",
    conda:
        "../envs/peh-acc.yaml"
    script:
        "../scripts/two_way_table.py"
