# The Paper 2 soil-crushing and separating device (section `Paper2 separator`).
tuberflow_case_component(paper2_separator
  separator_geometry.cc
  separator_machine.cc
  separator_model.cc
  separator_sensors.cc
  separator_spec.cc
  soil_tracker.cc)
