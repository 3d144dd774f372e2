"""Theory: closed-form physics that the case checks, the wavemakers and the validation all use
(waves.py: linear and second-order water waves, wavemaker transfer functions, spectra, solitary
waves), pure numpy, below every other part so that config can check a case with it."""
