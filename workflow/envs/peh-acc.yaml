# Software of every rule: the peh-acc package with its Python dependencies (pyproject.toml).
# pimpleFoam is not a conda package here: the rules that run it need OpenFOAM 1912 on PATH
# (Debian's `openfoam`; `.ci/setup` installs it). Used with `snakemake --use-conda`.
channels:
  - conda-forge
dependencies:
  - python >=3.10
  - pip
  - pip:
      - -e ../..
