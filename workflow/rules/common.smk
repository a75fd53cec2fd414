# The only place that turns the configuration into paths.
from pathlib import Path

from snakemake.utils import validate

validate(config, Path(workflow.basedir) / "workflow/schemas/config.schema.yaml")

RESULTS = config["results"]
SCENES = config["scenes"]
STUDIES = config["studies"]


wildcard_constraints:
    scene="|".join(SCENES),
    study="|".join(STUDIES),


def scene_file(wildcards):
    """Scene YAML of a scene name, relative paths taken from the workflow's folder."""
    path = Path(SCENES[wildcards.scene])
    return str(path if path.is_absolute() else Path(workflow.basedir) / path)


def final_targets():
    return [f"{RESULTS}/report.md"]
