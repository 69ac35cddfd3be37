# The 633 head chute with curved inserts, design option 1 (seed 7.2.1.1): a top section
# shaped around the stream's parabola, a high-angled flat plate and a bottom curve onto the
# chute floor. Same plant inputs as chute_633.yaml; only the geometry differs.
extends: chute_633.yaml
name: chute_633_option1
meshes:
  - name: chute
    file: ../../meshes/chute_633_option1.stl
    units: mm
    material: liner
