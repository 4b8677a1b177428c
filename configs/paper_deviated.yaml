# The paper string (configs/paper.yaml: 1000 m of drill pipe over a 200 m BHA) in a build-and-hold
# well: vertical to 400 m, built at 3 deg/30 m to 60 deg inclination (30 deg azimuth) by 1000 m, held
# to the bit; string-wall friction 0.3 (docs/DEVIATED.md). The path of the torque-and-drag chart
# (drill_env.torque_drag.CHART_STATIONS). Keys left out keep the paper case's values.
wellbore:
  friction: 0.3                # Coulomb friction factor string-wall [-]
  stations:                    # [measured depth m, inclination deg, azimuth deg], minimum curvature
    - [0.0, 0.0, 0.0]
    - [400.0, 0.0, 0.0]
    - [1000.0, 60.0, 30.0]
    - [1200.0, 60.0, 30.0]
