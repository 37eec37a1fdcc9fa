#include "server/mat_file.hpp"

#include <matio.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

namespace scole::server {

using nlohmann::json;

namespace {

// The header MATLAB writes begins so; SciPy's loadmat tells v4 from v5 by its first bytes.
constexpr const char* kHeader = "MATLAB 5.0 MAT-file, SCOLE Lab state-space model (units ft, slug, lb, s)";

struct MatCloser {
  void operator()(mat_t* m) const {
    if (m) Mat_Close(m);
  }
};
struct VarFreer {
  void operator()(matvar_t* v) const {
    if (v) Mat_VarFree(v);
  }
};
using MatVar = std::unique_ptr<matvar_t, VarFreer>;

// A temporary file removed when it goes out of scope (libmatio writes to a path only).
struct TempFile {
  std::string path;
  TempFile() {
    std::string pattern = (std::filesystem::temp_directory_path() / "scole-mat-XXXXXX").string();
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    const int fd = mkstemp(buf.data());
    if (fd < 0) throw std::runtime_error("cannot create a temporary file for the .mat");
    ::close(fd);
    path = buf.data();
  }
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
};

void write(mat_t* mat, MatVar var, const std::string& name) {
  if (!var) throw std::runtime_error("libmatio could not create the variable " + name);
  if (Mat_VarWrite(mat, var.get(), MAT_COMPRESSION_NONE) != 0) throw std::runtime_error("libmatio could not write " + name);
}

// A rows x cols double matrix from JSON rows (column-major, as MATLAB stores it).
void write_matrix(mat_t* mat, const char* name, const json& rows, std::size_t rows_n, std::size_t cols_n) {
  std::vector<double> data(rows_n * cols_n, 0.0);
  if (rows.size() != rows_n) throw std::runtime_error(std::string("malformed matrix ") + name);
  for (std::size_t i = 0; i < rows_n; ++i) {
    if (rows[i].size() != cols_n) throw std::runtime_error(std::string("malformed matrix ") + name);
    for (std::size_t j = 0; j < cols_n; ++j) data[j * rows_n + i] = rows[i][j].get<double>();
  }
  std::size_t dims[2] = {rows_n, cols_n};
  write(mat, MatVar(Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, data.data(), 0)), name);
}

void write_column(mat_t* mat, const char* name, const json& values) {
  std::vector<double> data;
  for (const auto& v : values) data.push_back(v.get<double>());
  std::size_t dims[2] = {data.size(), 1};
  write(mat, MatVar(Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, data.data(), 0)), name);
}

matvar_t* char_row(const char* name, const std::string& text) {
  std::size_t dims[2] = {1, text.size()};
  // A char variable of 8-bit characters (the names are ASCII: the kind checks them).
  return Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UINT8, 2, dims, const_cast<char*>(text.data()), 0);
}

void write_text(mat_t* mat, const char* name, const std::string& text) { write(mat, MatVar(char_row(name, text)), name); }

// A column cell array of char rows (MATLAB: names{3}; SciPy: an object array).
void write_cell(mat_t* mat, const char* name, const std::vector<std::string>& texts) {
  std::size_t dims[2] = {texts.size(), 1};
  MatVar cell(Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0));
  if (!cell) throw std::runtime_error(std::string("libmatio could not create the cell ") + name);
  for (std::size_t i = 0; i < texts.size(); ++i) {
    matvar_t* element = char_row(nullptr, texts[i]);
    if (!element) throw std::runtime_error(std::string("libmatio could not create an element of ") + name);
    Mat_VarSetCell(cell.get(), static_cast<int>(i), element);  // the cell owns it now
  }
  write(mat, std::move(cell), name);
}

std::vector<std::string> strings(const json& list) {
  std::vector<std::string> out;
  for (const auto& v : list) out.push_back(v.get<std::string>());
  return out;
}

std::vector<std::string> field_of_each(const json& list, const char* field) {
  std::vector<std::string> out;
  for (const auto& v : list) out.push_back(v.at(field).get<std::string>());
  return out;
}

}  // namespace

bool has_mat_form(const std::string& kind) { return kind == "state-space"; }

std::string state_space_mat(const json& r) {
  for (const char* k : {"A", "B", "C", "D", "n_states", "n_inputs", "n_outputs", "state_names", "input_names", "output_names"})
    if (!r.is_object() || !r.contains(k)) throw std::runtime_error(std::string("not a state-space result (no ") + k + ")");
  const std::size_t n = r.at("n_states"), ni = r.at("n_inputs"), no = r.at("n_outputs");
  TempFile file;
  {
    std::unique_ptr<mat_t, MatCloser> mat(Mat_CreateVer(file.path.c_str(), kHeader, MAT_FT_MAT5));
    if (!mat) throw std::runtime_error("libmatio could not create " + file.path);
    write_matrix(mat.get(), "A", r.at("A"), n, n);
    write_matrix(mat.get(), "B", r.at("B"), n, ni);
    write_matrix(mat.get(), "C", r.at("C"), no, n);
    write_matrix(mat.get(), "D", r.at("D"), no, ni);
    write_column(mat.get(), "frequencies_hz", r.at("frequencies_hz"));
    write_column(mat.get(), "damping", r.at("damping"));
    write_column(mat.get(), "mode_numbers", r.at("mode_numbers"));
    write_cell(mat.get(), "state_names", strings(r.at("state_names")));
    write_cell(mat.get(), "input_names", strings(r.at("input_names")));
    write_cell(mat.get(), "output_names", strings(r.at("output_names")));
    write_cell(mat.get(), "input_units", field_of_each(r.at("inputs"), "unit"));
    write_cell(mat.get(), "output_units", field_of_each(r.at("outputs"), "unit"));
    write_text(mat.get(), "convention", r.value("convention", std::string()));
    write_text(mat.get(), "units", "ft, slug, lb, s; q in slug^(1/2) ft; frequencies in Hz");
  }  // closed: everything is on disk
  std::ifstream in(file.path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in) throw std::runtime_error("cannot read back the .mat");
  return bytes.str();
}

}  // namespace scole::server
