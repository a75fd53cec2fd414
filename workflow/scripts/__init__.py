"""Glue run by the rules: each script calls the packages and writes what its rule declares."""
