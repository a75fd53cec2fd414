"""Gather the ACC choices and run summaries of every scene into one Markdown page."""

import json
import sys
from pathlib import Path

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (snakemake object)

out = Path(snakemake.output[0])  # noqa: F821
lines = ["# peh-acc report", ""]
for summary_path in snakemake.input.beam:  # noqa: F821
    scene_dir = Path(summary_path).parent.parent
    summary = json.loads(Path(summary_path).read_text())
    lines += [f"## {scene_dir.name}", ""]
    lines.append(
        f"Beam run: {summary['analysis']}, {summary['steps']} steps, "
        f"{summary['seconds']:.1f} s wall, {summary.get('ms_per_step', float('nan')):.2f} ms/step."
    )
    if "voltage_max_abs" in summary:
        lines.append(f"Full-coverage peak |voltage|: {summary['voltage_max_abs']:.4g} V.")
    lines.append("")
    for study_dir in sorted((scene_dir / "acc").iterdir()):
        if not study_dir.is_dir():
            continue
        lines += [f"### Study `{study_dir.name}`", ""]
        for js in sorted(study_dir.glob("*.json")):
            data = json.loads(js.read_text())
            lines += [f"`{js.name}`:", "", "```json", json.dumps(data, indent=2), "```", ""]
        for png in sorted(study_dir.glob("*.png")):
            lines += [f"![{study_dir.name}]({png.relative_to(out.parent)})", ""]
out.write_text("\n".join(lines) + "\n")
