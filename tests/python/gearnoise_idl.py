"""The ROS 2 message types of gearnoise (msgs/msg/) and the standard ones the
Cyclone DDS peers in this folder exchange with the node, as Cyclone IDL structs
(field order is the CDR layout: it must follow the .msg files)."""

from dataclasses import dataclass

from cyclonedds.idl import IdlStruct
from cyclonedds.idl.types import float64, int32, sequence, uint8, uint32, uint64


@dataclass
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: int32
    nanosec: uint32


@dataclass
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time
    frame_id: str


@dataclass
class ShaftState(IdlStruct, typename="gearnoise_msgs::msg::dds_::ShaftState_"):
    header: Header
    speed_rpm: float64
    torque_nm: float64


@dataclass
class JointState(IdlStruct, typename="sensor_msgs::msg::dds_::JointState_"):
    header: Header
    name: sequence[str]
    position: sequence[float64]
    velocity: sequence[float64]
    effort: sequence[float64]


@dataclass
class SurfaceProfile(IdlStruct, typename="gearnoise_msgs::msg::dds_::SurfaceProfile_"):
    header: Header
    gear: uint8
    kind: str
    amplitude_um: float64
    harmonic: uint32
    wavenumber_per_m: float64
    coordinate: str
    phase_rad: float64
    phase_distribution: str
    seed: uint64
    phases_rad: sequence[float64]
    heights_um: sequence[float64]


@dataclass
class VibrationBlock(IdlStruct, typename="gearnoise_msgs::msg::dds_::VibrationBlock_"):
    header: Header
    sample_rate_hz: float64
    mesh_phase: float64
    speed_rpm: float64
    torque_nm: float64
    accel_px: sequence[float64]
    accel_py: sequence[float64]
    accel_gx: sequence[float64]
    accel_gy: sequence[float64]
    bearing_force_px: sequence[float64]
    bearing_force_py: sequence[float64]
    bearing_force_gx: sequence[float64]
    bearing_force_gy: sequence[float64]
    dte_um: sequence[float64]


@dataclass
class HarmonicLevel(IdlStruct, typename="gearnoise_msgs::msg::dds_::HarmonicLevel_"):
    order: uint32
    frequency_hz: float64
    spl_px_db: float64
    spl_py_db: float64
    spl_min_db: float64
    spl_max_db: float64
    accel_px: float64
    accel_py: float64
    accel_gx: float64
    accel_gy: float64
    bearing_force_px: float64
    bearing_force_py: float64
    bearing_force_gx: float64
    bearing_force_gy: float64


@dataclass
class HarmonicSpl(IdlStruct, typename="gearnoise_msgs::msg::dds_::HarmonicSpl_"):
    header: Header
    speed_rpm: float64
    torque_nm: float64
    mesh_frequency_hz: float64
    revolutions: uint32
    harmonics: sequence[HarmonicLevel]
