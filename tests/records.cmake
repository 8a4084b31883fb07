# Record tests that need more than the unit-test defaults: the FEMA P695 records of the shared
# folder (label slow; exit 77 = skipped when the folder is absent) and the records CLI script.
isw_add_test(record_fema LABELS slow)
set_tests_properties(record_fema PROPERTIES SKIP_RETURN_CODE 77)
isw_add_script_test(records_cli records_cli.sh LABELS script)
