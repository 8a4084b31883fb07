# law.cmake - the friction-law table seen from the command line.
isw_add_script_test(law_cli law_cli.sh)
isw_add_script_test(law_plot law_plot.sh)
