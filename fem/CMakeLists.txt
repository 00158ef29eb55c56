# fem/: the deal.II finite-element library (in progress; see the FEM issue).
