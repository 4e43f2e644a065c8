"""A foreign FMU for testing masters: built with pythonfmu at test time
(its C++ wrapper is not this project's code). dy/dt = u - k*y, explicit Euler
per communication step, plus a counter and a Boolean."""
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real, Integer, Boolean


class ForeignIntegrator(Fmi2Slave):
    author = "dp-sim tests"
    description = "First-order lag written in Python"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.u = 0.0
        self.k = 0.5
        self.y = 1.0
        self.n = 0
        self.positive = True
        self.register_variable(Real("u", causality=Fmi2Causality.input))
        self.register_variable(Real("k", causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable))
        self.register_variable(Real("y", causality=Fmi2Causality.output))
        self.register_variable(Integer("n", causality=Fmi2Causality.output, variability=Fmi2Variability.discrete))
        self.register_variable(Boolean("positive", causality=Fmi2Causality.output, variability=Fmi2Variability.discrete))

    def do_step(self, current_time, step_size):
        self.y += step_size * (self.u - self.k * self.y)
        self.n += 1
        self.positive = self.y > 0.0
        return True
