# Core module 'world': see include/humanoid_mldof/world/.
