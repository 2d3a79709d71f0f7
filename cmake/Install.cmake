# install/export rules: added once the library has its public targets
