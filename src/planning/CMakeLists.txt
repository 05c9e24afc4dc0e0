# Core module 'planning': see include/humanoid_mldof/planning/.
