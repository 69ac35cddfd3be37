# The roll feeder with two deflector plates in the stream (seed 8.4.2, Fig. 176), which the
# seed found spread the impact over more of the segregation plate. Same plant inputs as
# roll_feeder.yaml; the deflectors are in meshes/roll_feeder_deflectors.stl.
extends: roll_feeder.yaml
name: roll_feeder_deflectors
meshes:
  - name: hopper
    file: ../../meshes/roll_feeder_hopper.stl
    units: mm
    material: steel
  - name: segregation_plate
    file: ../../meshes/segregation_plate.stl
    units: mm
    material: alumina
  - name: deflectors
    file: ../../meshes/roll_feeder_deflectors.stl
    units: mm
    material: alumina
