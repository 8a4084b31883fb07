# The spectrum-matched generator's choices (target tail, low-cut, check grid) recorded with its
# suites, in the cube and in the record library.
isw_add_script_test(synth_matched_cube synth_matched_cube.sh LABELS script)
