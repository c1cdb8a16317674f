#include "engine/folder_reports.h"

namespace isoring::engine {

FolderReports& folder_reports() {
  static FolderReports writers;
  return writers;
}

}  // namespace isoring::engine
