"""The paper's Table 1 (rows A-I) computed for the reference robots."""

from __future__ import annotations

from dataclasses import asdict, dataclass

import casadi as ca

from .robots import REFERENCE_ROBOTS, reference_chain
from .symbolic import build_model, identify_base_parameters
from .symbolic.baseparams import base_invdyn_function, base_regressor_function

# The paper's values: dof, dim rho, dim delta, dim beta, zeros, rows F, G, H, I
PAPER = {
    "scara": dict(dof=4, n_rho=2, n_delta=40, n_beta=10, zeros=[19, 40],
                  ops_regressor=327, ops_dynamics=328, ops_product=42, decrease=0.87),
    "industrial": dict(dof=6, n_rho=6, n_delta=60, n_beta=38, zeros=[87, 228],
                       ops_regressor=1796, ops_dynamics=2078, ops_product=282, decrease=0.86),
    "lwr": dict(dof=7, n_rho=3, n_delta=70, n_beta=45, zeros=[124, 315],
                ops_regressor=3003, ops_dynamics=3385, ops_product=382, decrease=0.89),
}

_NOT_ARITHMETIC = {ca.OP_INPUT, ca.OP_OUTPUT, ca.OP_CONST, ca.OP_PARAMETER}


def count_operations(f: ca.Function) -> int:
    """Arithmetic SX instructions of `f` (inputs, outputs and constants not counted)."""
    return sum(1 for k in range(f.n_instructions()) if f.instruction_id(k) not in _NOT_ARITHMETIC)


def product_function(zero_mask) -> ca.Function:
    """tau = Phi_beta beta with only the structurally non-zero regressor entries as inputs."""
    rows, cols = zero_mask.shape
    beta = ca.SX.sym("beta", cols)
    entries, taus = [], []
    for i in range(rows):
        terms = []
        for j in range(cols):
            if not zero_mask[i, j]:
                e = ca.SX.sym(f"phi_{i}_{j}")
                entries.append(e)
                terms.append(e * beta[j])
        taus.append(sum(terms[1:], terms[0]) if terms else ca.SX(0))
    return ca.Function("product", [ca.vertcat(*entries), beta], [ca.vertcat(*taus)],
                       ["phi_nz", "beta"], ["tau"])


@dataclass(frozen=True)
class TableRow:
    robot: str
    dof: int
    n_rho: int
    n_delta: int
    n_beta: int
    zeros: list[int]
    ops_regressor: int
    ops_dynamics: int
    ops_dynamics_full: int
    ops_product: int
    decrease: float
    base_parameters: list[str]

    def as_dict(self) -> dict:
        return asdict(self)


def table_row(robot: str) -> TableRow:
    chain = reference_chain(robot)
    model = build_model(chain)
    base = identify_base_parameters(model)
    ops_reg = count_operations(base_regressor_function(model, base))
    ops_dyn = count_operations(base_invdyn_function(model, base))
    ops_prod = count_operations(product_function(base.zero_mask))
    return TableRow(robot=robot, dof=chain.n, n_rho=chain.n_rho, n_delta=10 * chain.n,
                    n_beta=base.n_beta, zeros=list(base.zeros), ops_regressor=ops_reg,
                    ops_dynamics=ops_dyn, ops_dynamics_full=count_operations(model.invdyn),
                    ops_product=ops_prod, decrease=1.0 - ops_prod / ops_dyn,
                    base_parameters=list(base.names))


def table(robots=tuple(REFERENCE_ROBOTS)) -> list[TableRow]:
    return [table_row(r) for r in robots]
