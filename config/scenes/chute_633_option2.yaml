# The 633 head chute with curved inserts, design option 2 (seed 7.2.1.2): the simpler insert
# (straight lead-in, one rolled radius, one flat plate onto the floor). Same plant inputs as
# chute_633.yaml; only the geometry differs.
extends: chute_633.yaml
name: chute_633_option2
meshes:
  - name: chute
    file: ../../meshes/chute_633_option2.stl
    units: mm
    material: liner
