"""The `conro` command line (SPEC section 8)."""
