# Källström & Heintz (2020), reconnaissance, baseline Fix5: trained at a fixed area radius
# R = 5 km, tested at 5, 10 and 20 km (recon_base.yaml).
#   uavspec run specs/kallstrom2020/recon_fix5.yaml
extends: recon_base.yaml
name: kallstrom2020_recon_fix5
description: Källström & Heintz (2020) reconnaissance, trained at R = 5 km (Fix5).
overrides:
  scenario.parameters.R: 5000.0
