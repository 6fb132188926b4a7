# The paper's study (studies/paper.yaml) with the tooth compliance of the potential-energy method
# instead of the finite-element model: each tooth on its own elastic foundation (Sainsot), no
# load passed to the neighbouring teeth through the rim and the disc. Everything else, seed
# included, is the same, so the two reports differ only by the coupling between teeth.
extends: paper.yaml
name: paper-pem
title: "Optimization methods for spur gear dynamics: cases A-F, teeth uncoupled (potential-energy method)"

ste:
  compliance: potential_energy
  reference_compliance: finite_element

cases:
  D_stress: null                        # its constraint is on the FE root stress, which the potential-energy method does not give
