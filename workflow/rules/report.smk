# One page that gathers the chosen ranges and the run summaries.


rule report:
    input:
        acc=expand(f"{RESULTS}/{{scene}}/acc/{{study}}", scene=SCENES, study=STUDIES),
        beam=expand(f"{RESULTS}/{{scene}}/beam/summary.json", scene=SCENES),
    output:
        f"{RESULTS}/report.md",
    log:
        "logs/report.log",
    script:
        "../scripts/report.py"
