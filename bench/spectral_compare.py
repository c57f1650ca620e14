"""scipy half of bench/spectral_compare: pyFM's eigensolver call on the matrices written by
the `spectral_export` example. Prints one JSON line (seconds, residuals, peak memory)."""
import json
import sys
import time

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import eigsh


def read_operator(directory):
    raw = np.fromfile(f"{directory}/W.bin", dtype="<u8", count=2)
    n, nnz = int(raw[0]), int(raw[1])
    offset = 16
    row_ptr = np.fromfile(f"{directory}/W.bin", dtype="<u8", count=n + 1, offset=offset)
    offset += 8 * (n + 1)
    col_idx = np.fromfile(f"{directory}/W.bin", dtype="<u8", count=nnz, offset=offset)
    offset += 8 * nnz
    values = np.fromfile(f"{directory}/W.bin", dtype="<f8", count=nnz, offset=offset)
    w = sp.csr_matrix((values, col_idx.astype(np.int32), row_ptr.astype(np.int32)), shape=(n, n))
    mass = np.fromfile(f"{directory}/M.bin", dtype="<f8", offset=8)
    return w, mass


def peak_rss_mib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def main():
    directory = sys.argv[1]
    k = int(sys.argv[2]) if len(sys.argv) > 2 else 100
    w, mass = read_operator(directory)
    m = sp.diags(mass).tocsc()  # as pyFM: A = sparse diagonal area matrix
    start = time.perf_counter()
    eigenvalues, eigenvectors = eigsh(w, k=k, M=m, sigma=-0.01)
    seconds = time.perf_counter() - start
    peak = peak_rss_mib()  # before the residual check allocates its temporaries
    order = np.argsort(eigenvalues)
    eigenvalues, eigenvectors = eigenvalues[order], eigenvectors[:, order]
    m_phi_lambda = (mass[:, None] * eigenvectors) * eigenvalues[None, :]
    residual = np.linalg.norm(w @ eigenvectors - m_phi_lambda) / np.linalg.norm(m_phi_lambda)
    gram = eigenvectors.T @ (mass[:, None] * eigenvectors)
    orthonormality = np.abs(gram - np.eye(k)).max()
    print(json.dumps({
        "n": w.shape[0], "k": k, "seconds": round(seconds, 4),
        "residual": float(f"{residual:.3e}"), "orthonormality": float(f"{orthonormality:.3e}"),
        "peak_rss_mib": round(peak, 1),
        "lambda_1": float(eigenvalues[1]), "lambda_k": float(eigenvalues[-1]),
    }))


if __name__ == "__main__":
    main()
