#include "report/json_export.h"

#include "tools/json_writer.h"

namespace vpsim::report {

void WriteJson(const Document& d, double seconds, std::ostream& out) {
  JsonWriter json(out);
  json.BeginObject();
  json.Field("title", d.title);
  json.Field("seconds", seconds);
  json.Key("sections");
  json.BeginArray();
  for (const Section& s : d.sections) {
    json.BeginObject();
    json.Field("id", s.id);
    json.Field("title", s.title);
    json.Field("built", s.not_built.empty());
    if (!s.not_built.empty()) json.Field("not_built", s.not_built);
    json.Key("tables");
    json.BeginArray();
    for (const Table& t : s.tables) {
      json.BeginObject();
      json.Field("id", t.id);
      json.Field("caption", t.caption);
      json.Key("columns");
      json.BeginArray();
      for (const std::string& c : t.columns) json.Value(c);
      json.EndArray();
      json.Key("rows");
      json.BeginArray();
      for (const std::vector<Cell>& row : t.rows) {
        json.BeginArray();
        for (const Cell& c : row) {
          switch (c.kind) {
            case Cell::Kind::kText: json.Value(c.text); break;
            case Cell::Kind::kMeasured: json.Value(c.number); break;
            case Cell::Kind::kPaper:
              json.BeginObject();
              json.Field("paper", c.number);
              json.EndObject();
              break;
            case Cell::Kind::kUnavailable:
              json.BeginObject();
              json.Field("unavailable", c.text);
              json.EndObject();
              break;
          }
        }
        json.EndArray();
      }
      json.EndArray();
      json.EndObject();
    }
    json.EndArray();
    json.Key("figures");
    json.BeginArray();
    for (const Figure& f : s.figures) {
      json.BeginObject();
      json.Field("caption", f.caption);
      json.Field("inline_svg", !f.svg.empty());
      if (!f.image_path.empty()) json.Field("image_path", f.image_path);
      json.EndObject();
    }
    json.EndArray();
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
}

}  // namespace vpsim::report
