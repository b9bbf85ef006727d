# Identification: Fourier derivatives, static curves, rotary slopes, Ceres/NLopt fits of rom/ model
# families with covariance. Depends on rom, dynamics, datasets; Ceres and NLopt stay private.
wingrock_module(identification
  DEPENDS wingrock::rom wingrock::dynamics wingrock::datasets Eigen3::Eigen
  PRIVATE_DEPENDS Ceres::ceres NLopt::nlopt)
