#include "workbench/output/vtk_output.h"

#include "workbench/system/formatting.h"
#include "sim/model/assembly_fields.h"

#include <bit>
#include <cmath>
#include <cstring>

namespace rockdem::workbench {

namespace {

// The arrays of one file, laid out in its AppendedData block: each a UInt64 byte count, then
// the values. Offsets count from the byte after the block's '_'.
class Appended {
public:
    explicit Appended(std::size_t expected_bytes) { data_.reserve(expected_bytes); }  // no regrowth: a 200,000-disk frame is 57 MB

    // The DataArray element of `values`, its bytes appended.
    template <class T>
    std::string array(const char* type, const std::string& name, int components, const std::vector<T>& values) {
        const std::uint64_t bytes = values.size() * sizeof(T);
        std::string element = "<DataArray type=\"" + std::string(type) + "\"" + (name.empty() ? "" : " Name=\"" + name + "\"") +
                              " NumberOfComponents=\"" + std::to_string(components) + "\" format=\"appended\" offset=\"" +
                              std::to_string(data_.size()) + "\"/>\n";
        data_.append(reinterpret_cast<const char*>(&bytes), sizeof bytes);
        data_.append(reinterpret_cast<const char*>(values.data()), bytes);
        return element;
    }
    // A FieldData array: NumberOfTuples instead of components.
    template <class T>
    std::string field(const char* type, const std::string& name, const std::vector<T>& values) {
        std::string element = array(type, name, 1, values);
        element.replace(element.find("NumberOfComponents=\"1\""), 22, "NumberOfTuples=\"" + std::to_string(values.size()) + "\"");
        return element;
    }
    const std::string& data() const { return data_; }

private:
    std::string data_;
};

}  // namespace

std::string vtk_polydata(const sim::ShownPacking& a, const sim::MacroRow& row, const std::vector<std::int64_t>& broken_by_step) {
    const sim::DiskModel& d = a.model;
    const sim::Contacts& c = a.topology;
    const std::size_t n = a.disks(), m = a.contacts;
    // 14 doubles and an int per disk; 6 doubles, an int and four int64 per contact; headers.
    Appended out(n * (14 * 8 + 4) + m * (6 * 8 + 4 + 4 * 8) + 64 * 32);

    std::string field_data = "<FieldData>\n";
    field_data += out.field("Int64", "step", std::vector<std::int64_t>{row.step});
    field_data += out.field("Float64", "time_s", std::vector<double>{row.time});
    field_data += out.field("Float64", "strain", std::vector<double>{row.strain});
    field_data += out.field("Float64", "stress_pa", std::vector<double>{row.stress});
    if (!a.wall_y.empty()) field_data += out.field("Float64", "platen_y_m", a.wall_y);  // [0] bottom, [1] top: horizontal lines
    field_data += "</FieldData>\n";

    std::vector<double> displacement(3 * n, 0.0), velocity(3 * n, 0.0), points(3 * n, 0.0);
    std::vector<std::int32_t> role(n);
    for (std::size_t k = 0; k < n; ++k) {
        points[3 * k] = a.x[k];
        points[3 * k + 1] = a.y[k];
        displacement[3 * k] = a.x[k] - d.x0[k];
        displacement[3 * k + 1] = a.y[k] - d.y0[k];
        velocity[3 * k] = a.vx[k];
        velocity[3 * k + 1] = a.vy[k];
        role[k] = std::int32_t(d.role[k]);
    }
    std::string point_data = "<PointData Scalars=\"radius_m\">\n";
    point_data += out.array("Float64", "radius_m", 1, d.radius);
    point_data += out.array("Float64", "displacement_m", 3, displacement);
    point_data += out.array("Float64", "velocity_m_per_s", 3, velocity);
    point_data += out.array("Float64", "rotation_rad", 1, a.theta);
    point_data += out.array("Float64", "angular_velocity_rad_per_s", 1, a.omega);
    point_data += out.array("Float64", "axial_stress_pa", 1, sim::disk_axial_stress(a));
    point_data += out.array("Float64", "damage", 1, sim::disk_damage(a));
    point_data += out.array("Int32", "role", 1, role);  // 0 free, 1 bottom grip, 2 top grip
    point_data += "</PointData>\n";

    std::vector<std::int32_t> state(m);
    std::vector<double> normal_force(m), tangential_force(m), normal_stress(m), tangential_stress(m), normal_plastic(m), tangential_plastic(m);
    std::vector<std::int64_t> broken(m, -1), connectivity(2 * m), offsets(m);
    for (std::size_t k = 0; k < m; ++k) {
        const sim::ShownContactState s = a.state(k);
        state[k] = std::int32_t(sim::contact_view(s));
        const double area = c.length[k] * a.thickness;  // w t
        normal_stress[k] = s.normal_stress;
        tangential_stress[k] = s.tangential_stress;
        normal_force[k] = s.normal_stress * area;
        tangential_force[k] = s.tangential_stress * area;
        normal_plastic[k] = s.normal_plastic_strain;
        tangential_plastic[k] = s.tangential_plastic_strain;
        if (k < broken_by_step.size()) broken[k] = broken_by_step[k];
        connectivity[2 * k] = c.i[k];
        connectivity[2 * k + 1] = c.j[k];
        offsets[k] = std::int64_t(2 * k + 2);
    }
    std::string cell_data = "<CellData Scalars=\"state\">\n";
    cell_data += out.array("Int32", "state", 1, state);
    cell_data += out.array("Float64", "normal_force_n", 1, normal_force);
    cell_data += out.array("Float64", "tangential_force_n", 1, tangential_force);
    cell_data += out.array("Float64", "normal_stress_pa", 1, normal_stress);
    cell_data += out.array("Float64", "tangential_stress_pa", 1, tangential_stress);
    cell_data += out.array("Float64", "normal_plastic_strain", 1, normal_plastic);
    cell_data += out.array("Float64", "tangential_plastic_strain", 1, tangential_plastic);
    cell_data += out.array("Int64", "broken_by_step", 1, broken);
    cell_data += "</CellData>\n";

    std::string geometry = "<Points>\n" + out.array("Float64", "", 3, points) + "</Points>\n<Lines>\n";
    geometry += out.array("Int64", "connectivity", 1, connectivity);
    geometry += out.array("Int64", "offsets", 1, offsets);
    geometry += "</Lines>\n";

    // state: 0 elastic, 1 yielding, 2 softened to zero, 3 broken in tension, 4 broken in shear,
    // 5 re-closed, 6 frictional, 7 open (sim::ContactView).
    std::string xml = std::string("<?xml version=\"1.0\"?>\n<!-- rockdem: SI units as the field names say; contact state codes: ");
    for (int v = 0; v < sim::contact_view_count; ++v)
        xml += std::to_string(v) + " " + sim::contact_view_label(sim::ContactView(v)) + (v + 1 < sim::contact_view_count ? ", " : "");
    xml += "; role: 0 free, 1 bottom grip, 2 top grip -->\n";
    xml += std::string("<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"") +
           (std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian") + "\" header_type=\"UInt64\">\n<PolyData>\n";
    xml += field_data;
    xml += "<Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfVerts=\"0\" NumberOfLines=\"" + std::to_string(m) +
           "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
    xml += point_data + cell_data + geometry + "</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_";
    xml.reserve(xml.size() + out.data().size() + 32);
    xml += out.data();
    xml += "\n</AppendedData>\n</VTKFile>\n";
    return xml;
}

std::string vtk_collection(const std::vector<VtkCollectionEntry>& entries) {
    std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n<Collection>\n";
    for (const VtkCollectionEntry& e : entries)
        xml += "<DataSet timestep=\"" + format_number(e.time, "%.17g") + "\" group=\"\" part=\"0\" file=\"" + e.file + "\"/>\n";
    return xml + "</Collection>\n</VTKFile>\n";
}

}  // namespace rockdem::workbench
