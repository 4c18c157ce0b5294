# SPDX-License-Identifier: MIT
# The operators that get their own executable. Must name exactly the operators of the registry
# (src/tmo/registry.cpp); the tests Cli.EveryRegistryOperatorHasItsOwnExecutable and tests/tools/registry_test.cpp fail when they differ.
set(HDRTONE_OPERATOR_NAMES
    clamp equalize equalize-clamp gamma clamp-gamma
    reinhard02 drago03 reinhard05
    aces aces-hill hable agx pbr-neutral lottes reinhard-extended
    mantiuk08
    fattal02 ferradans11
)
