# Källström & Heintz (2020), reconnaissance, baseline Fix20: trained at a fixed area radius
# R = 20 km, tested at 5, 10 and 20 km (recon_base.yaml).
#   uavspec run specs/kallstrom2020/recon_fix20.yaml
extends: recon_base.yaml
name: kallstrom2020_recon_fix20
description: Källström & Heintz (2020) reconnaissance, trained at R = 20 km (Fix20).
overrides:
  scenario.parameters.R: 20000.0
