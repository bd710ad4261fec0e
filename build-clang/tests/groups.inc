T_GROUP(core)
T_GROUP(nii)
