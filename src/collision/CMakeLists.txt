# Core module 'collision': see include/humanoid_mldof/collision/.
