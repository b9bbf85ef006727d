# Campaign store and result files (HDF5). toml++ (private) parses import manifests.
wingrock_module(datasets DEPENDS Eigen3::Eigen PRIVATE_DEPENDS hdf5::hdf5 tomlplusplus::tomlplusplus)
