# Core module 'viz': see include/humanoid_mldof/viz/.
