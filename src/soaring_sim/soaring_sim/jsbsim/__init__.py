"""A six-degree-of-freedom JSBSim glider flown by the project's ESC.

``JSBSimVehicle`` (vehicle.py) implements soaring_sim.core.vehicle.Vehicle, so the dynamics node
and the in-process loop fly it with ``vehicle`` set to ``jsbsim:<aircraft>``: the ESC's dC_L/dt
integrates to a C_L target, an elevator loop tracks it and an aileron loop holds the bank
(inner_loops.py); the log wind shear W(z) is applied at the aircraft's height every step, and
the state and derived quantities are reported in the project's ENU frame and SI units
(aircraft.py). airframes.py identifies the point-mass Airframe of the same aircraft
(soaring_sim.core.species.AIRCRAFT), glide.py is the still-air glide test, climb_setup.py the
aircraft's default climb, and compare.py, plot.py and command.py (``compare_vehicles``) fly one
climb with both vehicles under the same ESC.

Nothing here imports rclpy; ``jsbsim`` (PyPI, pinned 1.3.3) is imported only when an aircraft is
loaded, so a missing JSBSim is a one-line error, not an import failure of the package.
"""
