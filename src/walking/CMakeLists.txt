# Core module 'walking': see include/humanoid_mldof/walking/.
