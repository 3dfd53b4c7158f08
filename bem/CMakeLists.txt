# libdoline-bem: 2-D elastostatic boundary elements and the analytical references.
doline_module(bem DEPS doline::io PRIVATE_DEPS GSL::gsl doline_lapack)
