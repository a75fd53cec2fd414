# Electrode ranges run one by one: a two-way coupled run warm-started from the
# condition's limit cycle with the new electrode, until its voltage settles again.
# Which ranges (every range of a two-way scene, or the ACC and best one-way ranges of a
# confirmed one-way scene) is range_names(); one-way ranges need no run at all: they are
# circuit solves on the recorded psi, all of a study in the acc_rank job. When the ACC
# choice is the best one-way range, the best range's job takes the ACC range's run.


rule warm_range:
    input:
        scene=f"{COND_DIR}/scene.json",
        source=f"{COND_DIR}/fsi/summary.json",
        choice=f"{COND_DIR}/acc/{{study}}/choice_{{study}}.json",
        ranges=f"{COND_DIR}/acc/{{study}}/ranges_{{study}}.json",
        twin=acc_twin,
    priority: range_priority
    output:
        summary=f"{COND_DIR}/ranges/{{study}}/{{range}}/summary.json",
    params:
        source_dir=lambda wildcards, input: str(Path(input.source).parent),
        warm_periods=config["warm_periods"],
    log:
        f"logs/{NAME}/{{condition}}/range_{{study}}_{{range}}.log",
    benchmark:
        f"{COND_DIR}/benchmarks/range_{{study}}_{{range}}.tsv"
    conda:
        "../envs/peh-acc.yaml"
    script:
        "../scripts/warm_range.py"
