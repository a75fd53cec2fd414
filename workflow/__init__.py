"""The Snakemake workflow: rules, schemas, glue scripts and report captions."""
