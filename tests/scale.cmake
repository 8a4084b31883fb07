# Scaling by the levels' own intensity measure (Sa(T1)) and the factor limits, end to end.
isw_add_script_test(run_sa run_sa.sh LABELS script)
