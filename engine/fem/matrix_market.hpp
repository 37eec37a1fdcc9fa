#pragma once
// Matrix Market coordinate files (math.nist.gov/MatrixMarket, "matrix coordinate real general"
// or "... symmetric", the lower triangle): the form SciPy (scipy.io.mmread), MATLAB and Octave
// read, so K and M can be handed to an outside eigensolver (bench/peers/scipy_eigsh.py).
// Values are written with 17 significant digits, so reading a written file back gives the
// same matrix bit for bit.
#include <iosfwd>
#include <string>

#include "engine/fem/assembly.hpp"

namespace scole {

// True when A equals its transpose exactly (then only its lower triangle is written).
bool exactly_symmetric(const SparseMatrix& A);

// Writes A; `comment` lines (without '%') go after the banner. Symmetric storage when A is
// exactly symmetric, else general.
void write_matrix_market(std::ostream& out, const SparseMatrix& A, const std::string& comment = "");

// Reads a coordinate real/integer matrix, general or symmetric (the other triangle filled in).
// Throws InputError("matrix_market", ...) on a malformed file.
SparseMatrix read_matrix_market(std::istream& in);

}  // namespace scole
