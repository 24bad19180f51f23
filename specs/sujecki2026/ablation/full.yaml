# Control: the study's sensors (27 sphere-cast rays x 5 + IMU 8 + target bearing 4 = 147).
extends: protocol.yaml
name: sujecki2026-ablation-full
