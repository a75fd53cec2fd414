# Structure-only scenes (no fluid): one beam run with full electrode coverage.


rule check_scene:
    input:
        scene_file,
    output:
        f"{RESULTS}/{{scene}}/scene.json",
    log:
        f"logs/{{scene}}/check_scene.log",
    shell:
        "python -m peh_scene check {input} > {output} 2> {log}"


rule beam:
    input:
        scene=scene_file,
        checked=rules.check_scene.output,
    output:
        npz=f"{RESULTS}/{{scene}}/beam/beam.npz",
        summary=f"{RESULTS}/{{scene}}/beam/summary.json",
    log:
        f"logs/{{scene}}/beam.log",
    benchmark:
        f"{RESULTS}/{{scene}}/beam/benchmark.tsv"
    shell:
        "python -m beam_solver run {input.scene} --out $(dirname {output.npz}) --quiet > {log} 2>&1"
