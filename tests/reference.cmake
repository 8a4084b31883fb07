# reference.cmake - the independent reference integrator (reference.h) beyond its unit test:
# the default method against it on the real FEMA records (slow), and `isosweep accuracy
# --reference independent` end to end on a tiny synthetic sample.
isw_add_test(reference_fema LABELS slow)
isw_add_script_test(accuracy_reference accuracy_reference.sh LABELS script)
