"""The `conro` command line."""
