# cube_export.cmake - the cube as other tools read it: xarray (both netCDF engines) on a real
# cube, and `isosweep export`'s tables.
isw_add_script_test(cube_xarray cube_xarray.sh LABELS script)
isw_add_script_test(cube_export cube_export.sh LABELS script)
