// GDAL datasets closed with GDALClose (which flushes and reports errors the destructor
// would swallow), owned by unique_ptr so that an exception never leaks one.
#pragma once

#include <gdal_priv.h>

#include <memory>

namespace slidewave::postproc {

struct GdalCloser {
  void operator()(GDALDataset* dataset) const {
    if (dataset) GDALClose(GDALDataset::ToHandle(dataset));
  }
};
using DatasetPtr = std::unique_ptr<GDALDataset, GdalCloser>;

}  // namespace slidewave::postproc
