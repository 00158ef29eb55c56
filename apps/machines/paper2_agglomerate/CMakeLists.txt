# The Paper 2 potato-soil agglomerate generation (section `Paper2 agglomerate`).
tuberflow_case_component(paper2_agglomerate
  agglomerate_geometry.cc
  agglomerate_machine.cc
  agglomerate_spec.cc
  agglomerate_stages.cc
  bed_height.cc
  compaction_rule.cc
  plot_agglomerate.cc)
