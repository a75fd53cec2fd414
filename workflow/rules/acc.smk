# The averaged curvature criterion on the full-coverage rotation field of a scene.


rule acc_rank:
    input:
        rules.beam.output.npz,
    output:
        directory(f"{RESULTS}/{{scene}}/acc/{{study}}"),
    log:
        f"logs/{{scene}}/acc_{{study}}.log",
    benchmark:
        f"{RESULTS}/{{scene}}/acc/{{study}}.benchmark.tsv"
    shell:
        "python -m acc rank {input} --study {wildcards.study} --out {output} > {log} 2>&1"
