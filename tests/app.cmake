# app.cmake - unit tests of the application layer (src/app): they link isw_app.
isw_add_test(suite LIBS isw_app)
isw_add_test(run LIBS isw_app)
