<?xml version="1.0"?>
<package format="2">
  <name>vs_drake</name>
  <version>0.1.0</version>
  <description>Models of vs_drake: the 3-DOF Cartesian robot and the turntable of
    Perez-Vidal et al. (2009), Section 6.</description>
  <maintainer email="dev@vs-drake.invalid">vs_drake developers</maintainer>
  <license>BSD-3-Clause</license>
</package>
