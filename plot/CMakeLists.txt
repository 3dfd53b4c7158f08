# libdoline-plot: PNG figures drawn with cairo.
doline_module(plot DEPS doline::io PRIVATE_DEPS PkgConfig::CAIRO)
