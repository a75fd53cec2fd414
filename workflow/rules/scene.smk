# One checked scene per condition: the base scene with the study's, the accuracy
# level's and the condition's overrides. Changing a condition's values changes its
# params, so that condition (and only it) runs again.


rule check_scene:
    input:
        BASE_SCENE,
    # before every coupled run (a few seconds each): rule priorities do not pass to the
    # jobs a run needs, so a run whose scene is not checked yet cannot be chosen first
    priority: SCENE_PRIORITY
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
