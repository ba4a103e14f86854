#include "vision/rig_yaml.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <Eigen/QR>
#include <yaml-cpp/yaml.h>

namespace ttlab::vision {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& camera,
                       const std::string& field, const std::string& problem) {
  std::string msg = source + ": ";
  if (!camera.empty()) msg += camera + ": ";
  if (!field.empty()) msg += field + ": ";
  throw std::runtime_error(msg + problem);
}

double number(const YAML::Node& node, const std::string& source, const std::string& camera,
              const std::string& field) {
  if (!node || !node.IsScalar()) fail(source, camera, field, "expected a number");
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(source, camera, field, "expected a number, got \"" + node.Scalar() + "\"");
  }
  // Beyond 1e12 (pixels or metres) a projection's products overflow double.
  if (!std::isfinite(value) || std::abs(value) > 1e12) {
    fail(source, camera, field, "expected a finite number of magnitude <= 1e12");
  }
  return value;
}

template <int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols> matrix(const YAML::Node& node, const std::string& source,
                                         const std::string& camera, const std::string& field) {
  Eigen::Matrix<double, Rows, Cols> m;
  if (!node || !node.IsSequence() || static_cast<int>(node.size()) != Rows) {
    fail(source, camera, field, "expected " + std::to_string(Rows) + " rows");
  }
  for (int r = 0; r < Rows; ++r) {
    const YAML::Node row = node[r];
    if (Cols == 1) {
      m(r, 0) = number(row, source, camera, field);
      continue;
    }
    if (!row.IsSequence() || static_cast<int>(row.size()) != Cols) {
      fail(source, camera, field, "row " + std::to_string(r) + ": expected " +
                                      std::to_string(Cols) + " numbers");
    }
    for (int c = 0; c < Cols; ++c) m(r, c) = number(row[c], source, camera, field);
  }
  return m;
}

void emitRow(YAML::Emitter& out, const double* values, int n) {
  out << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < n; ++i) out << values[i];
  out << YAML::EndSeq;
}

template <typename Derived>
void emitMatrix(YAML::Emitter& out, const Eigen::MatrixBase<Derived>& m) {
  out << YAML::BeginSeq;
  for (int r = 0; r < m.rows(); ++r) {
    Eigen::RowVectorXd row = m.row(r);
    emitRow(out, row.data(), static_cast<int>(row.size()));
  }
  out << YAML::EndSeq;
}

}  // namespace

Camera cameraFromProjection(const std::string& name, const Eigen::Matrix<double, 3, 4>& P_in,
                            int width_px, int height_px) {
  Eigen::Matrix<double, 3, 4> P = P_in;
  Eigen::Matrix3d M = P.leftCols<3>();
  const double det = M.determinant();
  if (!(std::abs(det) > 1e-12 * std::pow(M.norm(), 3))) {
    throw std::invalid_argument("cameraFromProjection: camera '" + name +
                                "': the left 3x3 of P is singular");
  }
  // P and -P are the same projective map; choose the sign that puts the scene in front (det > 0
  // because det K > 0 and det R = 1).
  if (det < 0.0) {
    P = -P;
    M = -M;
  }
  // RQ decomposition M = K R via QR of the row-reversed transpose.
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  J(0, 2) = J(1, 1) = J(2, 0) = 1.0;
  Eigen::HouseholderQR<Eigen::Matrix3d> qr((J * M).transpose());
  const Eigen::Matrix3d Q = qr.householderQ();
  const Eigen::Matrix3d Rt = qr.matrixQR().triangularView<Eigen::Upper>();
  Eigen::Matrix3d K = J * Rt.transpose() * J;
  Eigen::Matrix3d R_CW = J * Q.transpose();
  const Eigen::Vector3d signs(K(0, 0) < 0 ? -1.0 : 1.0, K(1, 1) < 0 ? -1.0 : 1.0,
                              K(2, 2) < 0 ? -1.0 : 1.0);
  K = K * signs.asDiagonal();
  R_CW = signs.asDiagonal() * R_CW;
  K /= K(2, 2);
  if (std::abs(K(0, 1)) > 1e-6 * K(0, 0)) {
    throw std::invalid_argument("cameraFromProjection: camera '" + name + "': K has skew " +
                                std::to_string(K(0, 1)) + ", expected 0");
  }
  Intrinsics in;
  in.fx_px = K(0, 0);
  in.fy_px = K(1, 1);
  in.cx_px = K(0, 2);
  in.cy_px = K(1, 2);
  in.width_px = width_px;
  in.height_px = height_px;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() = R_CW.transpose();
  // The centre is P's null vector: M C + p4 = 0.
  X_WC.translation() = -M.partialPivLu().solve(P.col(3));
  return Camera(name, in, X_WC);
}

std::string rigToYaml(const CameraRig& rig) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment(
      "ttlab camera rig. World W in m; camera x right, y down, z forward; pixel (0,0) = centre "
      "of the top-left pixel; P = K [R_CW | p_CW]");
  out << YAML::BeginMap << YAML::Key << "cameras" << YAML::Value << YAML::BeginSeq;
  for (const Camera& cam : rig.cameras) {
    const Intrinsics& in = cam.intrinsics();
    out << YAML::BeginMap;
    out << YAML::Key << "name" << YAML::Value << cam.name();
    out << YAML::Key << "image_size_px" << YAML::Value << YAML::Flow << YAML::BeginSeq
        << in.width_px << in.height_px << YAML::EndSeq;
    out << YAML::Key << "intrinsics" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "fx_px" << YAML::Value << in.fx_px;
    out << YAML::Key << "fy_px" << YAML::Value << in.fy_px;
    out << YAML::Key << "cx_px" << YAML::Value << in.cx_px;
    out << YAML::Key << "cy_px" << YAML::Value << in.cy_px;
    out << YAML::EndMap;
    out << YAML::Key << "X_WC" << YAML::Value << YAML::BeginMap;
    const Eigen::Vector3d p = cam.X_WC().translation();
    out << YAML::Key << "p_WC_m" << YAML::Value;
    emitRow(out, p.data(), 3);
    out << YAML::Key << "R_WC" << YAML::Value;
    emitMatrix(out, cam.X_WC().linear());
    out << YAML::EndMap;
    out << YAML::Key << "P" << YAML::Value;
    emitMatrix(out, cam.P());
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

CameraRig rigFromYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(source, "", "", std::string("invalid YAML: ") + e.what());
  }
  const YAML::Node cams = root.IsMap() ? root["cameras"] : YAML::Node();
  if (!cams || !cams.IsSequence()) fail(source, "", "cameras", "expected a list of cameras");
  CameraRig rig;
  std::set<std::string> names;
  for (std::size_t i = 0; i < cams.size(); ++i) {
    const YAML::Node cam = cams[i];
    std::string label = "camera " + std::to_string(i);
    if (!cam.IsMap()) fail(source, label, "", "expected a map");
    if (!cam["name"] || !cam["name"].IsScalar() || cam["name"].Scalar().empty()) {
      fail(source, label, "name", "expected a non-empty string");
    }
    const std::string name = cam["name"].Scalar();
    label = "camera '" + name + "'";
    if (!names.insert(name).second) fail(source, label, "name", "duplicate camera name");
    for (auto it = cam.begin(); it != cam.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (key != "name" && key != "image_size_px" && key != "intrinsics" && key != "X_WC" &&
          key != "P") {
        fail(source, label, key, "unknown field (known: name, image_size_px, intrinsics, X_WC, P)");
      }
    }
    const YAML::Node size = cam["image_size_px"];
    if (!size || !size.IsSequence() || size.size() != 2) {
      fail(source, label, "image_size_px", "expected [width, height]");
    }
    const double w = number(size[0], source, label, "image_size_px");
    const double h = number(size[1], source, label, "image_size_px");
    if (w < 1 || h < 1 || w > 1e6 || h > 1e6 || w != std::floor(w) || h != std::floor(h)) {
      fail(source, label, "image_size_px", "expected two integers in [1, 1000000]");
    }
    const bool has_pose = cam["intrinsics"] || cam["X_WC"];
    const bool has_P = static_cast<bool>(cam["P"]);
    if (!has_pose && !has_P) fail(source, label, "", "needs intrinsics + X_WC, or P");
    try {
      if (has_pose) {
        const YAML::Node in_node = cam["intrinsics"];
        if (!in_node || !in_node.IsMap()) fail(source, label, "intrinsics", "expected a map");
        Intrinsics in;
        in.fx_px = number(in_node["fx_px"], source, label, "intrinsics.fx_px");
        in.fy_px = number(in_node["fy_px"], source, label, "intrinsics.fy_px");
        in.cx_px = number(in_node["cx_px"], source, label, "intrinsics.cx_px");
        in.cy_px = number(in_node["cy_px"], source, label, "intrinsics.cy_px");
        in.width_px = static_cast<int>(w);
        in.height_px = static_cast<int>(h);
        const YAML::Node pose = cam["X_WC"];
        if (!pose || !pose.IsMap()) fail(source, label, "X_WC", "expected a map");
        Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
        X_WC.translation() = matrix<3, 1>(pose["p_WC_m"], source, label, "X_WC.p_WC_m");
        X_WC.linear() = matrix<3, 3>(pose["R_WC"], source, label, "X_WC.R_WC");
        Camera camera(name, in, X_WC);
        if (has_P) {
          const Eigen::Matrix<double, 3, 4> P = matrix<3, 4>(cam["P"], source, label, "P");
          // Compare up to scale and sign.
          const Eigen::Matrix<double, 3, 4> a = camera.P() / camera.P().norm();
          Eigen::Matrix<double, 3, 4> b = P / P.norm();
          if ((a - b).norm() > (a + b).norm()) b = -b;
          // Written so that a zero P (NaN after normalising) disagrees too.
          if (!((a - b).cwiseAbs().maxCoeff() <= 1e-6)) {
            fail(source, label, "P", "disagrees with intrinsics and X_WC");
          }
        }
        rig.cameras.push_back(std::move(camera));
      } else {
        const Eigen::Matrix<double, 3, 4> P = matrix<3, 4>(cam["P"], source, label, "P");
        rig.cameras.push_back(
            cameraFromProjection(name, P, static_cast<int>(w), static_cast<int>(h)));
      }
    } catch (const std::invalid_argument& e) {
      fail(source, label, "", e.what());
    }
  }
  return rig;
}

CameraRig readRigYaml(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": cannot open rig file");
  std::ostringstream text;
  text << file.rdbuf();
  return rigFromYaml(text.str(), path);
}

}  // namespace ttlab::vision
