# Script tests of the ground-motion commands (records spectrum / scale / synth) and the plot.
isw_add_script_test(records_gm_cli records_gm_cli.sh LABELS script)
isw_add_script_test(plot_spectra plot_spectra.sh LABELS script)
isw_add_script_test(fema_scale fema_scale.sh LABELS slow)
