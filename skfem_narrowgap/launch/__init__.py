"""Launch loads: base random vibration and acoustic noise on coupled panels.

Spectra (:mod:`~skfem_narrowgap.launch.spectra`, :mod:`~skfem_narrowgap.launch.bands`),
adaptive frequency sampling (:mod:`~skfem_narrowgap.launch.sampling`), random response from
transfer functions (:mod:`~skfem_narrowgap.launch.spectral_response`,
:mod:`~skfem_narrowgap.launch.random_result`), a panel under base random vibration
(:mod:`~skfem_narrowgap.launch.vibration`) and under acoustic noise
(:mod:`~skfem_narrowgap.launch.acoustic_loads`, :mod:`~skfem_narrowgap.launch.acoustic_noise`). SI
units, ``exp(i omega t)``.
"""

from .acoustic_noise import acoustic_response
from .bands import EXAMPLE_FAIRING_140DB, BandSpectrum
from .random_result import RandomResponse
from .sampling import SamplingWarning, UnboundedResponseError, integrate_adaptive
from .spectra import GEVS_COMPONENT_QUALIFICATION, AccelerationSpectrum
from .spectral_response import random_response
from .vibration import random_vibration

__all__ = ["AccelerationSpectrum", "BandSpectrum", "EXAMPLE_FAIRING_140DB",
           "GEVS_COMPONENT_QUALIFICATION", "RandomResponse", "SamplingWarning",
           "UnboundedResponseError", "acoustic_response", "integrate_adaptive",
           "random_response", "random_vibration"]
