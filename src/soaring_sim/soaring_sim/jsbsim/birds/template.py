"""The JSBSim aircraft file of a bird, written from its spec (birds/spec.py) by one template.

Units are SI where JSBSim takes them (M, M2, KG, KG*M2); the aerodynamic functions work in
JSBSim's own units (qbar in psf, areas in ft^2, lengths in ft), as its properties are.
"""

from __future__ import annotations

import math

from soaring_sim.jsbsim.birds.spec import (
    AILERON_TRAVEL_DEG,
    ELEVATOR_TRAVEL_DEG,
    LATERAL,
    TAIL_ARM_CHORDS,
    TAIL_VOLUME,
    BirdSpec,
)

_TEMPLATE = """<?xml version="1.0"?>
<fdm_config name="{name}" version="2.0" release="ALPHA">
  <fileheader>
    <author>soaring_sim.jsbsim.birds (generated; do not edit)</author>
    <description>{description}</description>
  </fileheader>
  <metrics>
    <wingarea unit="M2">{S:.6f}</wingarea>
    <wingspan unit="M">{b:.6f}</wingspan>
    <chord unit="M">{c:.6f}</chord>
    <htailarea unit="M2">{S_t:.6f}</htailarea>
    <htailarm unit="M">{l_t:.6f}</htailarm>
    <vtailarea unit="M2">0</vtailarea>
    <vtailarm unit="M">0</vtailarm>
    <location name="AERORP" unit="M"><x>0</x><y>0</y><z>0</z></location>
    <location name="EYEPOINT" unit="M"><x>0</x><y>0</y><z>0</z></location>
    <location name="VRP" unit="M"><x>0</x><y>0</y><z>0</z></location>
  </metrics>
  <mass_balance>
    <ixx unit="KG*M2">{Ixx:.6f}</ixx>
    <iyy unit="KG*M2">{Iyy:.6f}</iyy>
    <izz unit="KG*M2">{Izz:.6f}</izz>
    <ixz unit="KG*M2">0</ixz>
    <emptywt unit="KG">{m:.6f}</emptywt>
    <location name="CG" unit="M"><x>0</x><y>0</y><z>0</z></location>
  </mass_balance>
  <ground_reactions>
{contacts}
  </ground_reactions>
  <flight_control name="{name}">
    <channel name="Pitch">
      <aerosurface_scale name="Elevator Control">
        <input>fcs/elevator-cmd-norm</input>
        <range><min>{de_min:.6f}</min><max>{de_max:.6f}</max></range>
        <output>fcs/elevator-pos-rad</output>
      </aerosurface_scale>
    </channel>
    <channel name="Roll">
      <aerosurface_scale name="Aileron Control">
        <input>fcs/aileron-cmd-norm</input>
        <range><min>{da_min:.6f}</min><max>{da_max:.6f}</max></range>
        <output>fcs/left-aileron-pos-rad</output>
      </aerosurface_scale>
    </channel>
  </flight_control>
  <aerodynamics>
    <function name="aero/function/CL-wing">
      <description>the wing's lift coefficient against alpha (the paper's C_L)</description>
      <table>
        <independentVar lookup="row">aero/alpha-rad</independentVar>
        <tableData>
{lift_rows}
        </tableData>
      </table>
    </function>
    <axis name="LIFT">
{lift}
    </axis>
    <axis name="DRAG">
      <function name="aero/coefficient/CDwbh">
        <description>the paper's polar C_D0 + k C_L^2; separated flow past stall</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <sum>
            <value>{CD0:.6f}</value>
            <product>
              <value>{k:.8f}</value>
              <property>aero/function/CL-wing</property>
              <property>aero/function/CL-wing</property>
            </product>
            <table>
              <independentVar lookup="row">aero/alpha-rad</independentVar>
              <tableData>
{separated_rows}
              </tableData>
            </table>
          </sum>
        </product>
      </function>
    </axis>
    <axis name="SIDE">
{side}
    </axis>
    <axis name="ROLL">
{roll}
    </axis>
    <axis name="PITCH">
{pitch}
    </axis>
    <axis name="YAW">
{yaw}
    </axis>
  </aerodynamics>
</fdm_config>
"""

_CONTACT = """    <contact type="STRUCTURE" name="{name}">
      <location unit="M"><x>0</x><y>{y:.6f}</y><z>{z:.6f}</z></location>
      <static_friction>0.8</static_friction>
      <dynamic_friction>0.5</dynamic_friction>
      <spring_coeff unit="N/M">{spring:.1f}</spring_coeff>
      <damping_coeff unit="N/M/SEC">{damping:.1f}</damping_coeff>
    </contact>"""

_TERM = """      <function name="aero/coefficient/{name}">
        <description>{description}</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
{factors}
        </product>
      </function>"""


def _term(name: str, description: str, *factors: str | float) -> str:
    """One aerodynamic function: qbar S times ``factors`` (property names, or numbers; a
    moment's reference length first)."""
    lines = [f'          <value>{f:.6f}</value>' if isinstance(f, float)
             else f'          <property>{f}</property>' for f in factors]
    return _TERM.format(name=name, description=description, factors='\n'.join(lines))


def _rows(pairs: list[tuple[float, float]], indent: str) -> str:
    return '\n'.join(f'{indent}{x:.6f} {y:.6f}' for x, y in pairs)


def aircraft_xml_text(spec: BirdSpec) -> str:
    """The whole aircraft file of ``spec``."""
    a = spec.airframe
    span, chord = spec.span_m, spec.chord_m
    Ixx, Iyy, Izz = spec.inertia_kgm2
    stall = spec.alpha_stall_rad
    separated = [(-math.radians(40.0), 1.0), (-stall - math.radians(10.0), 0.3), (-stall, 0.0),
                 (stall, 0.0), (stall + math.radians(10.0), 0.3), (math.radians(40.0), 1.0)]
    weight_N = a.m_kg * 9.81
    contacts = '\n'.join(_CONTACT.format(name=n, y=y, z=z, spring=20.0 * weight_N / 0.05,
                                         damping=2.0 * weight_N)
                         for n, y, z in (('BELLY', 0.0, -0.1), ('LEFT_TIP', -span / 2, 0.0),
                                         ('RIGHT_TIP', span / 2, 0.0)))
    L = LATERAL
    roll = '\n'.join([
        _term('Clb', 'roll of sideslip', 'metrics/bw-ft', 'aero/beta-rad', L['Cl_beta']),
        _term('Clp', 'roll damping (strip theory)', 'metrics/bw-ft', 'aero/bi2vel',
              'velocities/p-aero-rad_sec', spec.Cl_p),
        _term('Clr', 'roll of yaw rate, C_L/4 (strip theory)', 'metrics/bw-ft', 'aero/bi2vel',
              'velocities/r-aero-rad_sec', 'aero/function/CL-wing', 0.25),
        _term('Clda', 'roll control (wing twist)', 'metrics/bw-ft',
              'fcs/left-aileron-pos-rad', L['Cl_da'])])
    pitch = '\n'.join([
        _term('Cm0', 'pitching moment at zero alpha', 'metrics/cbarw-ft', spec.Cm_0),
        _term('Cmalpha', 'static stability', 'metrics/cbarw-ft', 'aero/alpha-rad',
              spec.Cm_alpha),
        _term('Cmq', 'pitch damping of the tail', 'metrics/cbarw-ft', 'aero/ci2vel',
              'velocities/q-aero-rad_sec', spec.Cm_q),
        _term('Cmde', 'the tail as elevator', 'metrics/cbarw-ft', 'fcs/elevator-pos-rad',
              spec.Cm_de)])
    yaw = '\n'.join([
        _term('Cnb', 'weathercock stability', 'metrics/bw-ft', 'aero/beta-rad', L['Cn_beta']),
        _term('Cnp', 'yaw of roll rate, -C_L/8 (strip theory)', 'metrics/bw-ft', 'aero/bi2vel',
              'velocities/p-aero-rad_sec', 'aero/function/CL-wing', -0.125),
        _term('Cnr', 'yaw damping', 'metrics/bw-ft', 'aero/bi2vel', 'velocities/r-aero-rad_sec',
              L['Cn_r']),
        _term('Cnda', 'adverse yaw of roll control', 'metrics/bw-ft',
              'fcs/left-aileron-pos-rad', L['Cn_da'])])
    de, da = math.radians(ELEVATOR_TRAVEL_DEG), math.radians(AILERON_TRAVEL_DEG)
    return _TEMPLATE.format(
        name=spec.name, description=f'{spec.name}: the paper\'s {a.name} (m {a.m_kg} kg, S '
        f'{a.S_m2} m2, AR {a.AR}) as a six-degree-of-freedom glider',
        S=a.S_m2, b=span, c=chord, S_t=TAIL_VOLUME * a.S_m2 / TAIL_ARM_CHORDS,
        l_t=TAIL_ARM_CHORDS * chord, Ixx=Ixx, Iyy=Iyy, Izz=Izz, m=a.m_kg, contacts=contacts,
        de_min=-de, de_max=de, da_min=-da, da_max=da,
        lift_rows=_rows(spec.lift_table(), ' ' * 10),
        separated_rows=_rows(separated, ' ' * 16), CD0=a.CD0, k=float(a.k_induced),
        lift=_term('CLwbh', 'lift of the wing', 'aero/function/CL-wing'),
        side=_term('CYb', 'side force of sideslip', 'aero/beta-rad', L['Cy_beta']),
        roll=roll, pitch=pitch, yaw=yaw)
