"""Files written whole or not at all, for every package of the project.

A reader (a resumed run, OpenFOAM polling the exchange directory, Snakemake checking a
job's outputs) sees the old file or the new one, never a part: each file is written to a
hidden temporary name beside its target and renamed onto it when complete (``os.replace``
is atomic on one file system); a failure removes the temporary. It imports no other
package of the project, so each of them may use it.
"""

from .atomic import atomic_dir, atomic_path, write_bytes, write_files, write_json, write_text

__all__ = ["atomic_path", "atomic_dir", "write_bytes", "write_text", "write_json", "write_files"]
