"""Plants: the PlantModel, the REMUS 100 yaw, sway-yaw and 6-DOF models, the matched
(teacher) plant, disturbances, and the plant library (registry)."""
