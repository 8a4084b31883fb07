# The install: `cmake --install` into a temporary prefix, the man page, and the installed
# binary's report.
isw_add_script_test(install install.sh LABELS script ARGS ${PROJECT_BINARY_DIR})
