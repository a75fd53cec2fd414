# One checked scene per condition: the base scene with the study's, the accuracy
# level's and the condition's overrides. Changing a condition's values changes its
# params, so that condition (and only it) runs again.


rule check_scene:
    input:
        BASE_SCENE,
    output:
        f"{COND_DIR}/scene.json",
    params:
        sets=lambda wildcards: set_args(wildcards.condition),
    log:
        f"logs/{NAME}/{{condition}}/check_scene.log",
    conda:
        "../envs/peh-acc.yaml"
    shell:
        "python -m peh_scene check {input} {params.sets} > {output} 2> {log}"
