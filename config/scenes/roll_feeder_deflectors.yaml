# The roll feeder with two deflector plates in the stream (seed 8.4.2, Fig. 176), which the
# seed found spread the impact over more of the segregation plate. Same plant inputs as
# roll_feeder.yaml. The deflectors are two combs across the roll's 4 m (meshes/roll_feeder/,
# tools/cad/roll_feeder.py): their teeth, a third of a 1 m pitch wide and staggered by 0.5 m,
# give this 0.5 m slice one tooth of each comb (upper at y -0.25..-0.083, lower at
# 0.083..0.25) with the middle third falling free.
extends: roll_feeder.yaml
name: roll_feeder_deflectors
meshes:
  - name: hopper
    file: ../../meshes/roll_feeder/hopper.stl
    units: mm
    material: steel
  - name: supply_gates
    file: ../../meshes/roll_feeder/supply_gates.stl
    units: mm
    material: steel
  - name: end_cheeks
    file: ../../meshes/roll_feeder/end_cheeks.stl
    units: mm
    material: steel
  - name: segregation_plate
    file: ../../meshes/roll_feeder/segregation_plate.stl
    units: mm
    material: alumina
  - name: deflector_upper
    file: ../../meshes/roll_feeder/deflector_upper.stl
    units: mm
    material: alumina
  - name: deflector_lower
    file: ../../meshes/roll_feeder/deflector_lower.stl
    units: mm
    material: alumina
