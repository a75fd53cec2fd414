# The two-way power optimum of the conditions the config names (two_way_search:): range
# and load searched on coupled runs, each warm-started from the nearest finished run's
# limit cycle; the energy balance fitted on the search's load step beside it; then the
# one-way best segmented design (3 segments on their own loads) and the one-way best
# single-load wiring (3 segments in series or parallel on one load) two-way, loads scaled.


rule two_way_search:
    input:
        scene=f"{COND_DIR}/scene.json",
        record=record,
        summary=run_summary,
        designs=f"{COND_DIR}/designs.json",
    output:
        search=f"{COND_DIR}/two_way_search/search.json",
        table=f"{COND_DIR}/two_way_search/search.csv",
    params:
        budget=lambda wildcards: search_budget(),
        warm_periods=config["warm_periods"],
        # the segmented and wired designs run two-way: the one-way best of this many
        # segments on their own loads, and on one load (series or parallel)
        segments=3,
    log:
        f"logs/{NAME}/{{condition}}/two_way_search.log",
    benchmark:
        f"{COND_DIR}/benchmarks/two_way_search.tsv"
    conda:
        "../envs/peh-acc.yaml"
    script:
        "../scripts/two_way_search.py"


# the study's robust power design (one range and load for every condition) run two-way on
# each searched condition, from its search's best run: what it loses there, two-way
rule two_way_robust:
    input:
        scene=f"{COND_DIR}/scene.json",
        record=record,
        summary=run_summary,
        search=f"{COND_DIR}/two_way_search/search.json",
        robust=f"{STUDY_DIR}/robust.csv",
    output:
        robust=f"{COND_DIR}/two_way_search/robust.json",
    params:
        warm_periods=config["warm_periods"],
    log:
        f"logs/{NAME}/{{condition}}/two_way_robust.log",
    benchmark:
        f"{COND_DIR}/benchmarks/two_way_robust.tsv"
    conda:
        "../envs/peh-acc.yaml"
    script:
        "../scripts/two_way_search.py"
