# Core module 'benchmark': see include/humanoid_mldof/benchmark/.
