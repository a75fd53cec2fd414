# The full-coverage run of a condition: coupled to pimpleFoam when the scene has a
# fluid (to its limit cycle), the beam alone when it does not (no mesh, no fluid job).
# The run directory keeps its checkpoints when a job fails or is killed (Snakemake
# removes only the declared outputs), so the same command resumes where it stopped.


rule fsi:
    input:
        scene=f"{COND_DIR}/scene.json",
        source=warm_source,
    output:
        summary=f"{COND_DIR}/fsi/summary.json",
        npz=f"{COND_DIR}/fsi/beam.npz",
        table=f"{COND_DIR}/fsi/coupling.csv",
    params:
        run_dir=f"{COND_DIR}/fsi",
        warm=warm_start_arg,
    priority: fsi_priority
    log:
        f"logs/{NAME}/{{condition}}/fsi.log",
    benchmark:
        f"{COND_DIR}/benchmarks/fsi.tsv"
    conda:
        "../envs/peh-acc.yaml"
    shell:
        "python -m beam_solver fsi {input.scene} --out {params.run_dir} --restart-changed "
        "--processes {threads} {params.warm} --quiet > {log} 2>&1 || {{ echo 'fsi {wildcards.condition} failed; end of {log}:' >&2; "
        "tail -n 25 {log} >&2; exit 1; }}"


rule beam:
    input:
        scene=f"{COND_DIR}/scene.json",
    output:
        npz=f"{COND_DIR}/beam/beam.npz",
        summary=f"{COND_DIR}/beam/summary.json",
    log:
        f"logs/{NAME}/{{condition}}/beam.log",
    benchmark:
        f"{COND_DIR}/benchmarks/beam.tsv"
    conda:
        "../envs/peh-acc.yaml"
    shell:
        "python -m beam_solver run {input.scene} --out $(dirname {output.npz}) --quiet "
        "> {log} 2>&1 || {{ tail -n 25 {log} >&2; exit 1; }}"
