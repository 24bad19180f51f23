# Källström & Heintz (2020), reconnaissance, baseline Fix10: trained at a fixed area radius
# R = 10 km, tested at 5, 10 and 20 km (recon_base.yaml).
#   uavspec run specs/kallstrom2020/recon_fix10.yaml
extends: recon_base.yaml
name: kallstrom2020_recon_fix10
description: Källström & Heintz (2020) reconnaissance, trained at R = 10 km (Fix10).
overrides:
  scenario.parameters.R: 10000.0
