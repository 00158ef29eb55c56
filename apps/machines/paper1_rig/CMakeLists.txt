# The Paper 1 validation rig (section `Paper1 rig`), and the rig as the validation model.
tuberflow_case_component(paper1_rig
  rig_geometry.cc
  rig_machine.cc
  rig_model.cc
  rig_sensors.cc
  rig_spec.cc)
