"""Firmware-in-the-loop checks of the C controller on a simulated ATmega2560 (simavr)."""

from wallspec.verify.firmware.runner import FirmwareError, FirmwareResult, run_firmware, toolchain_missing

__all__ = ["FirmwareError", "FirmwareResult", "run_firmware", "toolchain_missing"]
