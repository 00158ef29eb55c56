#!/usr/bin/python3
"""Largest stable velocity-Verlet time step of a bonded bed state, from its linearised stiffness.

    /usr/bin/python3 inputs/paper2/stable_time_step.py STATE.h5 [STATE.h5 ...]

STATE.h5 is a dem checkpoint (e.g. agglomerate.h5). The free soil spheres carry 6 degrees of
freedom each (translation u, rotation theta; clump members are held fixed: their clumps are ~600
times heavier). Every intact parallel bond (Potyondy & Cundall 2004; dem/bonds.h) and every
touching pair (Hertz-Mindlin, sticking: S_n = 2 E* sqrt(R* d), S_t = 8 G* sqrt(R* d)) adds the
stiffness of its contact-point displacement
    u = u_b - u_a + l_b n x theta_b + l_a n x theta_a       (l = R - overlap/2, the lever arms)
with K_u = k_n n n^T + k_t (I - n n^T), and for a bond also of the relative rotation theta_b -
theta_a with K_theta = S_t J n n^T + S_n J/2 (I - n n^T) (A = pi R_B^2, J = pi R_B^4 / 2,
R_B = R; Table 3: S_n = 1.7e8, S_t = 9e7 N/m^3). The largest eigenvalue omega_max^2 of
M^-1 K (M: m for translations, 2/5 m R^2 for rotations) gives the undamped stability limit of
velocity Verlet, dt_crit = 2 / omega_max. Printed per state: bonds, contacts, omega_max and
dt_crit for the bonds alone, the contacts alone and both. Needs python3-h5py, python3-scipy.
"""
import sys

import h5py
import numpy as np
from scipy.sparse import coo_matrix, diags
from scipy.sparse.linalg import eigsh
from scipy.spatial import cKDTree

S_N, S_T = 1.7e8, 9e7          # Table 3 [N/m^3]
E_SOIL, NU_SOIL = 1.2012e6, 0.30  # Table 1 (E = 2 G (1 + nu)) [Pa]
BOND_STATE_FROM_END = 12


def cross_matrix(n):
    """[n]_x with [n]_x v = n x v, for an array of vectors (k, 3) -> (k, 3, 3)."""
    z = np.zeros(len(n))
    return np.stack([np.stack([z, -n[:, 2], n[:, 1]], 1), np.stack([n[:, 2], z, -n[:, 0]], 1),
                     np.stack([-n[:, 1], n[:, 0], z], 1)], 1)


def assemble(n_dof, ia, ib, n, la, lb, k_n, k_t, kr_n=None, kr_t=None):
    """Stiffness triplets of pairs (a, b) in the 6-dof numbering (u: 6i..6i+2, theta: 6i+3..)."""
    P = np.einsum("ki,kj->kij", n, n)
    I3 = np.eye(3)[None]
    Ku = k_n[:, None, None] * P + k_t[:, None, None] * (I3 - P)
    X = cross_matrix(n)
    # u = B q, q = (u_a, th_a, u_b, th_b): B = [-I, la [n]x, I, lb [n]x]
    blocks = [-np.broadcast_to(I3, Ku.shape), la[:, None, None] * X, np.broadcast_to(I3, Ku.shape),
              lb[:, None, None] * X]
    rows, cols, vals = [], [], []
    base = [6 * ia, 6 * ia + 3, 6 * ib, 6 * ib + 3]
    for p in range(4):
        for q in range(4):
            blk = np.einsum("kji,kjl,klm->kim", blocks[p], Ku, blocks[q])  # B_p^T K B_q
            add(rows, cols, vals, base[p], base[q], blk)
    if kr_n is not None:
        Kr = kr_n[:, None, None] * P + kr_t[:, None, None] * (I3 - P)
        for p, sp in ((1, -1.0), (3, 1.0)):
            for q, sq in ((1, -1.0), (3, 1.0)):
                add(rows, cols, vals, base[p], base[q], sp * sq * Kr)
    r, c, v = np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)
    keep = (r >= 0) & (c >= 0)
    return coo_matrix((v[keep], (r[keep], c[keep])), shape=(n_dof, n_dof)).tocsr()


def add(rows, cols, vals, r0, c0, blk):
    for i in range(3):
        for j in range(3):
            rows.append(np.where(r0 >= 0, r0 + i, -1))
            cols.append(np.where(c0 >= 0, c0 + j, -1))
            vals.append(blk[:, i, j])


def analyse(path):
    with h5py.File(path, "r") as f:
        gid = f["id"][...].ravel()
        x = f["position"][...]
        R = f["radius"][...].ravel()
        m = f["mass"][...].ravel()
        clump = f["clump"][...].ravel()
        owner, key = f["pair_owner"][...].ravel(), f["pair_key"][...].ravel()
        data = f["pair_data"][...]
    state = data[:, data.shape[1] - BOND_STATE_FROM_END]
    free = clump == 0
    dof_of = -np.ones(len(gid), dtype=np.int64)
    dof_of[free] = np.arange(free.sum())
    n_dof = 6 * int(free.sum())
    index = {int(g): k for k, g in enumerate(gid)}

    def pair_geometry(a, b):
        d = x[b] - x[a]
        dist = np.linalg.norm(d, axis=1)
        overlap = R[a] + R[b] - dist
        return d / dist[:, None], R[a] - 0.5 * overlap, R[b] - 0.5 * overlap, overlap

    # bonds
    sel = (state == 1.0) & (owner < key)
    ba = np.array([index[int(o)] for o in owner[sel]], dtype=np.int64)
    bb = np.array([index[int(o)] for o in key[sel]], dtype=np.int64)
    n, la, lb, _ = pair_geometry(ba, bb)
    RB = np.minimum(R[ba], R[bb])
    A, J = np.pi * RB ** 2, 0.5 * np.pi * RB ** 4
    K_bond = assemble(n_dof, dof_of[ba], dof_of[bb], n, la, lb, S_N * A, S_T * A, S_T * J, 0.5 * S_N * J)
    # touching soil-soil pairs (Hertz-Mindlin, sticking)
    t = cKDTree(x[free])
    idx_free = np.where(free)[0]
    pairs = t.query_pairs(2 * R[free].max(), output_type="ndarray")
    ca, cb = idx_free[pairs[:, 0]], idx_free[pairs[:, 1]]
    n, la, lb, ov = pair_geometry(ca, cb)
    touch = ov > 0
    ca, cb, n, la, lb, ov = ca[touch], cb[touch], n[touch], la[touch], lb[touch], ov[touch]
    E_star = E_SOIL / (2 * (1 - NU_SOIL ** 2))
    G_soil = E_SOIL / (2 * (1 + NU_SOIL))
    G_star = G_soil / (2 * (2 - NU_SOIL))
    R_star = R[ca] * R[cb] / (R[ca] + R[cb])
    a_c = np.sqrt(R_star * ov)
    K_contact = assemble(n_dof, dof_of[ca], dof_of[cb], n, la, lb, 2 * E_star * a_c, 8 * G_star * a_c)
    mass = np.repeat(m[free], 6).reshape(-1, 6)
    mass[:, 3:] *= 0.4 * (R[free] ** 2)[:, None]
    inv_sqrt_m = diags(1.0 / np.sqrt(mass.ravel()))
    print("%s: %d free spheres, %d intact bonds, %d touching soil pairs" % (path, free.sum(), len(ba), len(ca)))
    for name, K in (("bonds", K_bond), ("contacts", K_contact), ("bonds + contacts", K_bond + K_contact)):
        lam = eigsh(inv_sqrt_m @ K @ inv_sqrt_m, k=1, which="LA", return_eigenvectors=False, tol=1e-4)[0]
        w = np.sqrt(lam)
        print("  %-17s omega_max = %8.0f rad/s   dt_crit = 2/omega_max = %.3e s" % (name, w, 2 / w))


if __name__ == "__main__":
    for p in sys.argv[1:]:
        analyse(p)
