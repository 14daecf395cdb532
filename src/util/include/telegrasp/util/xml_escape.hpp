// Text for XML and HTML (JUnit reports, the validation report's HTML and SVG).
#pragma once

#include <string>

namespace telegrasp {

/// s safe as element text or a quoted attribute value: & < > " ' escaped, newlines and tabs as
/// character references, other control characters (not allowed in XML 1.0) as spaces.
std::string xml_escape(const std::string& s);

}  // namespace telegrasp
