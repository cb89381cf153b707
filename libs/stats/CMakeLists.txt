# stats: validation metrics, designs of experiments, response surfaces, desirability.
soilbin_library(NAME stats PUBLIC_DEPS soilbin::core Eigen3::Eigen PRIVATE_DEPS Boost::boost)
